"""The oracle: a privileged planner on the true map plus a path follower (navigator.py).

plan.py is the only importer of OMPL; validity.py and follow.py are pure numpy.
"""
from bulletnav.navigators.oracle.navigator import OracleNavigator, oracle_feasible, oracle_plan

__all__ = ["OracleNavigator", "oracle_feasible", "oracle_plan"]
