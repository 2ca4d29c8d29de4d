"""Spec sheets of designs and selections (work in progress: filled in by the spec-sheet work)."""

from __future__ import annotations

__all__ = ["spec_sheet"]


def spec_sheet(design, **options):
    """The spec sheet of a :class:`~seadesign.design.SpringDesign` or a selection."""
    raise NotImplementedError("spec sheets are not implemented yet")
