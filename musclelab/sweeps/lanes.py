"""The vectorised kernel (placeholder while it is written: every lane runs through simulate)."""

from .run import run_one


def covered(lane) -> bool:
    return False


def run_kernel(out, indices, lanes, duration, samples):
    for i, lane in zip(indices, lanes):
        run_one(out, i, lane, duration, samples)
