"""The benchmarks run from the checkout's root (model files by relative path)."""

import os
from pathlib import Path

os.chdir(Path(__file__).resolve().parents[1])
