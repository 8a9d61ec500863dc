"""What is measured: the sensor models (24)–(25) and their imperfections, telemetry, the readout
of a measured set from the plant's state (numpy only).

- :mod:`.sensors` — ``Sensors``, ``SensorBank``, ``Readout``, observability (PBH)
"""
from .sensors import Readout, SensorBank, SensorModel, Sensors

__all__ = ["SensorModel", "Sensors", "SensorBank", "Readout"]
