"""Evaluation: motion-quality metrics, simulated users, the two-stage vs one-stage study.

>>> from dualmotion.evaluate import motion_errors
>>> motion_errors(designed, reference).euler_mse  # doctest: +SKIP
"""

from dualmotion.evaluate.metrics import MotionErrors, euler_mse, geodesic_error, motion_errors, position_error

__all__ = ["MotionErrors", "euler_mse", "geodesic_error", "motion_errors", "position_error"]
