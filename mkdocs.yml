site_name: aptrl-torchrl
site_description: TorchRL components for transfer RL between MuJoCo tasks (APT-RL)
repo_url: https://github.com/aptrl-torchrl/aptrl-torchrl
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true
markdown_extensions:
  - tables
  - admonition
  - pymdownx.superfences
  - toc:
      permalink: true
validation:
  nav:
    omitted_files: info       # the results pages are reached from results/index.md
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
nav:
  - Getting started: index.md
  - Tutorials:
      - APT-RL in your own loop: tutorials/own_loop.md
      - A new robot from YAML: tutorials/new_robot.md
      - Sweeps, local and Ray: tutorials/sweeps.md
      - Reading a report: tutorials/reading_a_report.md
  - Reference:
      - Script options: reference/options.md
      - Scripts, runs and resuming: scripts.md
      - Tasks and sources: tasks.md
      - Measures and baselines: measures.md
      - Architecture: architecture.md
      - API: reference/api.md
  - Results: results/index.md
  - Design decisions: design.md
  - Research log: research_log.md
