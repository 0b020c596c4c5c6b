"""The pose-model adapters, one per output format, in the order they are tried."""

from vision.pose.adapters.base import Adapter, Mismatch
from vision.pose.adapters.blazepose import BlazePoseAdapter
from vision.pose.adapters.heatmap import HeatmapAdapter
from vision.pose.adapters.movenet import MoveNetAdapter
from vision.pose.adapters.simcc import SimccAdapter
from vision.pose.adapters.yolo_pose import YoloPoseAdapter

ADAPTERS: dict[str, type[Adapter]] = {
    a.format: a for a in (HeatmapAdapter, SimccAdapter, YoloPoseAdapter, MoveNetAdapter,
                          BlazePoseAdapter)
}

__all__ = ["ADAPTERS", "Adapter", "Mismatch"]
