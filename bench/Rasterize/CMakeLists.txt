# Benchmarks of the tiled and block rasterizers, ImageViewRef and the block cache.
vw_add_benchmark(bench_image_rasterize BenchRasterize.cc LIBRARIES vwImage)
