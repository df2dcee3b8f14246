import os
import sys
import warnings
from pathlib import Path

os.environ.setdefault("RL_WARNINGS", "False")
os.environ.setdefault("APTRL_BOOTSTRAP_REPS", "200")  # reports' intervals: 10x fewer resamples
sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(1, str(Path(__file__).parents[1] / "trainers"))  # the scripts' script_support
warnings.filterwarnings("ignore", category=UserWarning, module="torchrl")

import torch  # noqa: E402

torch.set_num_threads(1)  # the suite runs on 2 cores; several torch threads only contend
