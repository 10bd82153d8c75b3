"""A symbolic engine: reachable sets of safe nets as binary decision diagrams (CUDD via ``dd``).

It stores sets of markings, not markings, so nets of 10^47 markings count exactly in
seconds where the structure lets the diagram stay small. See docs/analysis.md.
"""

from .space import SymbolicStateSpace, UnsafeWitness, symbolic_state_space

__all__ = ["SymbolicStateSpace", "UnsafeWitness", "symbolic_state_space"]
