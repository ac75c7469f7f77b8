"""Hand device adapters: each reads on its own thread and queues timestamped HandFrames.

`base` (Device, DeviceFrame, DeviceUnavailable) needs nothing optional; each device module
imports its own optional package when a device is constructed: `ultraleap` (websockets),
`osc` (python-osc), `webcam` (mediapipe, OpenCV); `replay` needs nothing.
"""
from studio.runtime.devices.base import Device, DeviceFrame, DeviceUnavailable, State

__all__ = ["Device", "DeviceFrame", "DeviceUnavailable", "State"]
