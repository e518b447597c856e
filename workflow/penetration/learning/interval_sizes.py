"""How many training drops the prediction intervals need (learning/prediction_intervals.py), in
a module of plain arithmetic that config.py reads too, to refuse a config before any job."""
from __future__ import annotations

import math
from typing import Sequence


def calibration_drops(calibration_fraction: float, n_train: int) -> int:
    """The training drops the split conformal interval holds out to calibrate."""
    return int(round(calibration_fraction * n_train))


def shortfall(confidence_levels: Sequence[float], calibration_fraction: float, cv_plus_folds: int, n_train: int) -> str | None:
    """Why n_train training drops are too few for the prediction intervals of these settings
    (config prediction_intervals; None if enough): the split conformal's calibration share
    and the CV+ folds. The conformal quantile at level c is the ceil((m + 1) c)-th of m
    residuals, which exists for m >= c / (1 - c): 9 calibration drops at 90 %."""
    n_calibration = calibration_drops(calibration_fraction, n_train)
    needed = max(1, *(math.ceil(c / (1.0 - c) - 1e-9) for c in confidence_levels))
    if not needed <= n_calibration < n_train - 1:
        return (f"config key 'prediction_intervals.calibration_fraction': {calibration_fraction} leaves "
                f"{n_calibration} of {n_train} training drops to calibrate; the "
                f"{max(confidence_levels):.0%} level needs {needed}, and at least 2 must remain to fit")
    if cv_plus_folds > n_train:
        return f"config key 'prediction_intervals.cv_plus_folds': {cv_plus_folds} folds of {n_train} training drops"
    return None
