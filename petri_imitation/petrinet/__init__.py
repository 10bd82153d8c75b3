"""The Place/Transition net engine: nets, markings, the firing rule, structure, composition.

This subpackage imports nothing else of petri_imitation; every layer above
stands on it.
"""

from .compose import union
from .errors import (
    DuplicateIdError,
    InvalidArcError,
    InvalidMarkingError,
    NetStructureError,
    NotEnabledError,
    PetriNetError,
    UnknownNodeError,
)
from .examples import THESIS_EXAMPLE_SEQUENCE, parallel_buffers, thesis_example_net, token_ring
from .marking import MAX_COUNT, Marking, NamedMarking
from .net import Arc, PetriNet, Place, Transition
from .structure import (
    classify,
    is_connected,
    is_extended_free_choice,
    is_free_choice,
    is_marked_graph,
    is_ordinary,
    is_pure,
    is_state_machine,
    self_loops,
    sink_places,
    sink_transitions,
    source_places,
    source_transitions,
)

__all__ = [
    "MAX_COUNT", "Arc", "DuplicateIdError", "InvalidArcError", "InvalidMarkingError", "Marking",
    "NamedMarking", "NetStructureError", "NotEnabledError", "PetriNet", "PetriNetError",
    "Place", "THESIS_EXAMPLE_SEQUENCE", "Transition", "UnknownNodeError", "classify",
    "is_connected", "is_extended_free_choice", "is_free_choice", "is_marked_graph",
    "is_ordinary", "parallel_buffers", "is_pure", "is_state_machine", "self_loops", "sink_places",
    "sink_transitions", "source_places", "source_transitions", "thesis_example_net", "token_ring", "union",
]
