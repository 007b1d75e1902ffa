"""The Ankle lab (model.md §12): two activations drive the soleus and the tibialis anterior on a
hinge; the foot moves, and the torque–angle plane shows the postures the way the force–length
plane shows A, B, C.

:mod:`.snapshot` computes what a setting shows (no widgets); :mod:`.figures` draws it;
:mod:`.lab` is the tab, its controls and its status line.
"""

from .lab import AnkleLab
from .snapshot import AnkleSetting, AnkleSnapshot, take_ankle

__all__ = ["AnkleLab", "AnkleSetting", "AnkleSnapshot", "take_ankle"]
