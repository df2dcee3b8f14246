import os
import sys
import warnings
from pathlib import Path

os.environ.setdefault("RL_WARNINGS", "False")
sys.path.insert(0, str(Path(__file__).parent))
warnings.filterwarnings("ignore", category=UserWarning, module="torchrl")

import torch  # noqa: E402

torch.set_num_threads(1)  # the suite runs on 2 cores; several torch threads only contend
