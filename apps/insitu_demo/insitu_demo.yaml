# The images of apps/insitu_demo (reference: docs/config.md). The domain is
# the periodic cube [0, 2 pi]^3; `tracer` (0 to 1) is advected by the
# vortices, `vorticity_z` (-2 to 2) is the steady flow's spin about z.
# Every 10 steps: an isosurface of the tracer from three views, two slices
# (tracer and vorticity) from two, and a volume of the tracer from two.
image: {width: 320, height: 240}
output: {directory: insitu_demo_images, name: "{scene}_{view}_{step:4}"}
scenes:
  - name: surface
    trigger: {every_steps: 10}
    background: [0.05, 0.05, 0.08]
    isosurfaces: [{field: tracer, level: 0.25, color: [0.95, 0.7, 0.3]}]
    views:
      - {name: orbit, count: 3, elevation: 25, distance: 16, center: [3.14159, 3.14159, 3.14159]}
  - name: slices
    trigger: {every_steps: 10}
    slices:
      - {field: tracer, point: [3.14159, 3.14159, 3.14159], normal: [0, 0, 1], colormap: viridis, range: [0, 1]}
      - {field: vorticity_z, point: [3.14159, 1.5708, 3.14159], normal: [0, 1, 0], colormap: coolwarm, range: [-2, 2]}
    views:
      - {name: orbit, count: 2, azimuth: 30, elevation: 35, distance: 16, center: [3.14159, 3.14159, 3.14159]}
  - name: volume
    trigger: {every_steps: 10}
    volume:
      field: tracer
      colormap: plasma
      range: [0, 1]
      extinction: [[0, 0], [0.1, 0], [0.4, 2], [1, 8]]
    views:
      - {name: top, eye: [3.14159, 3.14159, 20], target: [3.14159, 3.14159, 3.14159], up: [0, 1, 0]}
      - {name: side, eye: [3.14159, -14, 5], target: [3.14159, 3.14159, 3.14159], up: [0, 0, 1]}
