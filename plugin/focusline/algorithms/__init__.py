from .distortion_grid import DistortionGridAlgorithm
from .warp_layer import WarpLayerAlgorithm
from .warp_map import WarpMapAlgorithm

__all__ = ["DistortionGridAlgorithm", "WarpLayerAlgorithm", "WarpMapAlgorithm"]
