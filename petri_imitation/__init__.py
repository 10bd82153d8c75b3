"""petri_imitation: learn a task by watching it, model it as a Petri net, recover from errors.

The layers, bottom up: :mod:`petri_imitation.petrinet` (the engine),
:mod:`petri_imitation.analysis` (state space and structure),
:mod:`petri_imitation.pnml` (exchange format), and the learning pipeline above.
"""

import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .petrinet import Marking, NotEnabledError, PetriNet, PetriNetError, union

__version__ = "0.1.0"

#: The engine's names offered here, imported on first use: ``import petri_imitation`` loads no numpy, so
#: that the command line (:mod:`petri_imitation.cli`) can choose its BLAS threads before numpy loads.
_ENGINE_NAMES = frozenset({"Marking", "NotEnabledError", "PetriNet", "PetriNetError", "union"})


def __getattr__(name: str) -> Any:
    if name in _ENGINE_NAMES:
        from . import petrinet

        return getattr(petrinet, name)
    raise AttributeError(f"module 'petri_imitation' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_ENGINE_NAMES})


def _install_notebook_display() -> None:
    """In an IPython session (Jupyter), show nets, reachability graphs and trees as pictures.

    The engine never imports the drawing layer, so its hook is attached from here, at the
    top, and only where IPython runs: a script or a command does not load the drawing layer
    (networkx, scipy) to start. Elsewhere, ``petri_imitation.drawing.notebook.install()``.
    """
    if "IPython" in sys.modules:
        from .drawing.notebook import install

        install()


_install_notebook_display()

__all__ = ["Marking", "NotEnabledError", "PetriNet", "PetriNetError", "union", "__version__"]
