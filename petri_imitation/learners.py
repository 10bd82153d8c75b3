"""What the package's learners share: one :class:`NotFittedError`, scikit-learn's own kind.

The learners (``motion``: AffinityPropagation, KMedoids, WardClustering, DMP, HMMSimilarity;
``vision``: SelfOrganizingMap) are scikit-learn estimators; using one before ``fit``
raises this error in every layer. It is a :class:`~petri_imitation.PetriNetError` and a
``sklearn.exceptions.NotFittedError`` (so also a ``ValueError`` and an ``AttributeError``),
so code written for either catches it. This module imports scikit-learn: only the learners
import it, not the net engine.
"""

from __future__ import annotations

from sklearn.exceptions import NotFittedError as _SklearnNotFittedError

from .petrinet.errors import PetriNetError

__all__ = ["NotFittedError"]


class NotFittedError(PetriNetError, _SklearnNotFittedError):
    """A learner was used before ``fit``; the message names the learner and what to call."""
