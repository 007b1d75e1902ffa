"""Many scenarios at once: :func:`sweep` runs lanes together and gives a :class:`Sweep`."""

from .outcomes import Sweep, concatenate
from .run import sweep

__all__ = ["Sweep", "concatenate", "sweep"]
