"""Transmissions, in the ROS format and the older PR2 format."""

from __future__ import annotations

from dataclasses import dataclass

from ._common import _LAYOUT, _LINE, Attrib, nan_equal
from .raw import RawElement

__all__ = ["Actuator", "Transmission", "TransmissionJoint"]


@dataclass(slots=True, frozen=True, kw_only=True)
class TransmissionJoint:
    """A joint a transmission drives, with its hardware interfaces."""

    name: str
    hardware_interfaces: tuple[str, ...] = ()
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Actuator:
    """An actuator of a transmission.

    ``tag`` is ``actuator`` in the ROS format; the PR2 format also has
    ``leftActuator``/``rightActuator``.
    """

    name: str
    mechanical_reduction: float | None = None
    hardware_interfaces: tuple[str, ...] = ()
    tag: str = "actuator"
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE


@nan_equal
@dataclass(slots=True, frozen=True, kw_only=True)
class Transmission:
    """A transmission, in the ROS format (``<type>`` child) or the older PR2 format
    (``type=`` attribute, ``legacy=True``)."""

    name: str
    type: str | None = None
    legacy: bool = False
    joints: tuple[TransmissionJoint, ...] = ()
    actuators: tuple[Actuator, ...] = ()
    mechanical_reduction: float | None = None
    extras: tuple[RawElement, ...] = ()
    extra_attrib: Attrib = ()
    line: int | None = _LINE
    layout: str | None = _LAYOUT
