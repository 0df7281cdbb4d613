"""Vehicle parameters over MAVLink: read a few by name, set them and confirm the echo."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mav

from vcpp_mavlink.link import LinkError, VehicleLink


def read_params(link: VehicleLink, names: list[str], timeout_s: float = 1.5, retries: int = 3) -> dict[str, float | None]:
    """{name: value}; None for a parameter this vehicle does not have (no answer after retries)."""
    out: dict[str, float | None] = {}
    for name in names:
        out[name] = _ask(link, name, lambda n=name: link.mav.param_request_read_send(
            link.target_system, link.target_component, n.encode(), -1), timeout_s, retries)
    return out


def set_params(link: VehicleLink, values: dict[str, float], timeout_s: float = 1.5, retries: int = 3) -> None:
    """Set each parameter and wait for the vehicle's PARAM_VALUE echo holding the new value."""
    for name, value in values.items():
        send = lambda n=name, v=value: link.mav.param_set_send(
            link.target_system, link.target_component, n.encode(), float(v), mav.MAV_PARAM_TYPE_REAL32)
        got = _ask(link, name, send, timeout_s, retries)
        if got is None or abs(got - float(value)) > 1e-3 * max(1.0, abs(float(value))):
            raise LinkError(f"parameter {name}: set to {value:g}, the vehicle holds {got}")


def _ask(link: VehicleLink, name: str, send, timeout_s: float, retries: int) -> float | None:
    for _ in range(retries + 1):
        send()
        while True:
            msg = link.receive(("PARAM_VALUE",), timeout_s)
            if msg is None:
                break
            if _param_id(msg) == name:
                return float(msg.param_value)
    return None


def _param_id(msg) -> str:
    pid = msg.param_id
    return pid.decode(errors="replace").rstrip("\x00") if isinstance(pid, bytes) else str(pid).rstrip("\x00")
