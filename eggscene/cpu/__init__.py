"""The CPU reference: the lighting formula in float64 numpy (`reference`) on triangles
rasterised as the GPU does (`raster`). No GL."""
