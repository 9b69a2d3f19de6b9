"""Evaluation of a simulated trial (ROS-free): the trial record, report.json, the plots.

``TrialRecord`` accumulates what happened (simulator events, sampled body states, per-UAV ground
truth trajectories, control and mission states, mission counters, detections, maps);
``build_report`` turns a record and the arena into the report dict; ``write_plots`` draws the
paper's Fig. 21, 22 and 25 analogues.  The ROS adapter that fills a record is
wall_building.trial.recorder; the runner is wall_building.trial.runner (``run_trial``).
"""
from .record import TrialRecord
from .report import build_report, pattern_order_violations, wall_bricks
from .progress import ProgressTracker, format_progress

__all__ = ['TrialRecord', 'build_report', 'pattern_order_violations', 'wall_bricks',
           'ProgressTracker', 'format_progress']
