# The images of apps/fortran_demo: every 5 steps, an isosurface of the
# advected density, a slice of the velocity and a volume of the density,
# each from two views.
image: {width: 160, height: 120}
output: {directory: fortran_demo_images, name: "{scene}_{view}_{step:4}"}
scenes:
  - name: blob
    trigger: {every_steps: 5}
    isosurfaces: [{field: density, level: 1.8, color: [0.9, 0.6, 0.3]}]
    slices: [{field: vx, point: [0.5, 0.5, 0.02], normal: [0, 0, 1], colormap: coolwarm, range: [-1, 1]}]
    views:
      - {name: orbit, count: 2, elevation: 30, center: [0.5, 0.5, 0.5]}
  - name: cloud
    trigger: {every_steps: 5}
    volume:
      field: density
      colormap: plasma
      range: [1, 3]
      extinction: [[1, 0], [1.2, 2], [3, 20]]
    views:
      - {name: top, eye: [0.5, 0.5, 3], target: [0.5, 0.5, 0.5], up: [0, 1, 0]}
      - {name: side, eye: [0.5, -2.5, 0.5], target: [0.5, 0.5, 0.5], up: [0, 0, 1]}
