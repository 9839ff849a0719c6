"""Shared check for the tests: a figure file exists and is not blank."""
import pathlib

import numpy as np


def assert_figure(path) -> None:
    """The PNG exists and draws something: its pixels vary, and over 1 % of them differ
    from the most common (background) colour."""
    import matplotlib.image as mpimg

    path = pathlib.Path(path)
    assert path.is_file() and path.stat().st_size > 1000, path
    img = mpimg.imread(path)[..., :3]
    flat = img.reshape(-1, 3)
    colours, counts = np.unique(np.round(flat, 2), axis=0, return_counts=True)
    background = colours[np.argmax(counts)]
    drawn = np.any(np.abs(np.round(flat, 2) - background) > 0.02, axis=1).mean()
    assert flat.std() > 0.01 and drawn > 0.01, (path, float(flat.std()), float(drawn))
