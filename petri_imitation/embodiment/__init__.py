"""The embodiment: what the robot senses (a sensor giving frames) and does (a body carrying out actions).

:mod:`.protocols` defines the protocols and the values that cross them; the worlds implement
them (the physical pymunk world with the NAO arms and the camera, and the fast symbolic world).
"""

from .protocols import Action, ActionKind, BlockView, Body, Embodiment, Frame, Outcome, Percept, Perception, Sensor

__all__ = ["Action", "ActionKind", "BlockView", "Body", "Embodiment", "Frame", "Outcome", "Percept", "Perception",
           "Sensor"]
