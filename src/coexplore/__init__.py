"""coexplore: multi-robot frontier exploration (coExplore and baselines), simulator and evaluation.

The C++ core is available as :mod:`coexplore._core`; the Python-facing wrappers live in
:mod:`coexplore.frontiers`. Sub-packages ``allocation``, ``sim`` and ``evaluation`` never import
rospy; ``coexplore.ros`` holds the nodes.
"""

__version__ = "0.1.0"
