"""What the scripts in `trainers/` share, one job per module: typed settings from the config
(`typed_settings`), run folders (`run_folders`), the command line (`cli`), launches and
resumes (`launch`), and building and training the runs (`training`). Only the scripts read
config keys; the library never does."""
