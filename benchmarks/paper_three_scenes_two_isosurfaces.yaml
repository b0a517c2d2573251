# The paper's in-situ step (Table 3, case 3) on the P = 2, n = 240 spheres:
# three scenes of two isosurfaces each (an opaque inner shell under a
# translucent outer one, as in its Fig. 7), each from the same ring of six
# orbit views, 18 images of 1024x512, for publish_against_render
# (docs/performance.md, "In-situ publish against standalone renders").
image: {width: 1024, height: 512}
output: {directory: publish_against_render_out/publish, queue_depth: 18}
scenes:
  - name: shells_a
    isosurfaces:
      - {field: distance, level: 0.9, color: [0.3, 0.8, 0.4]}
      - {field: distance, level: 1.1, color: [0.8, 0.8, 0.8], opacity: 0.5}
    views: [{name: ring, count: 6, elevation: 20}]
  - name: shells_b
    isosurfaces:
      - {field: distance, level: 0.8, color: [0.3, 0.8, 0.4]}
      - {field: distance, level: 1.2, color: [0.8, 0.8, 0.8], opacity: 0.5}
    views: [{name: ring, count: 6, elevation: 20}]
  - name: shells_c
    isosurfaces:
      - {field: distance, level: 1.0, color: [0.3, 0.8, 0.4]}
      - {field: distance, level: 1.3, color: [0.8, 0.8, 0.8], opacity: 0.5}
    views: [{name: ring, count: 6, elevation: 20}]
