"""`with_options_before`: a saved APT-RL config that predates an option reads as its run ran."""

from __future__ import annotations

from omegaconf import OmegaConf

from aptrl_torchrl.run.saved_config import OPTIONS_BEFORE, source_frames, with_options_before


def test_a_config_without_an_option_gets_the_value_its_run_ran_with():
    saved = {"loss": {"advantage": "worth"}, "collector": {"init_random_frames": 2000}}
    filled = with_options_before(saved)
    for key, value in OPTIONS_BEFORE.items():
        assert OmegaConf.select(filled, key) == value
    assert filled.loss.advantage == "worth"
    assert "return_guard" not in saved["loss"]  # the saved config is not changed


def test_a_config_that_names_every_option_comes_back_equal():
    named = OmegaConf.create({})
    for key in OPTIONS_BEFORE:
        OmegaConf.update(named, key, "set", force_add=True)
    assert with_options_before(named) == named


def test_null_source_frames_are_half_of_the_warm_up():
    collector = OmegaConf.create({"init_random_frames": 2000, "source_frames": None})
    assert source_frames(collector) == 1000
    assert source_frames(OmegaConf.create({"init_random_frames": 2000})) == 0
