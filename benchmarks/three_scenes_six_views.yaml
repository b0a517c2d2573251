# One in-situ step of the P = 2, n = 240 spheres: three scenes sharing the
# field (an isosurface, a slice, a volume), each from the same ring of six
# orbit views, 1024x512, for publish_against_render (docs/performance.md,
# "In-situ publish against standalone renders").
image: {width: 1024, height: 512}
output: {directory: publish_against_render_out/publish, queue_depth: 18}
scenes:
  - name: surface
    isosurfaces: [{field: distance, level: 1.0}]
    views: [{name: ring, count: 6, elevation: 20}]
  - name: slice
    slices: [{field: distance, point: [1, 0.5, 0.5], normal: [0, 0, 1], colormap: viridis, range: [0, 2]}]
    views: [{name: ring, count: 6, elevation: 20}]
  - name: volume
    volume: {field: distance, colormap: plasma, range: [0, 2], gaussian: {centre: 1.0, width: 0.1, peak: 6}, unit_distance: 0.1}
    views: [{name: ring, count: 6, elevation: 20}]
