# yaml-language-server: $schema=../docs/eggscene.schema.json
# Fig. 4 (task 1): the spinning egg with per-vertex normals from the surface's partial
# derivatives, a white shiny material and one yellow light. It turns about a tilted axis, so
# about x, y and z at once, as the lab's egg does.
title: "Fig. 4: the spinning egg lit by a yellow light"
window: {size: [800, 800], background: [0, 0, 0]}

camera:
  eye: [0, 0, 20]
  target: [0, 0, 0]
  fov_y: 70

materials:
  white_shiny: {ambient: [1, 1, 1], diffuse: [1, 1, 1], specular: [1, 1, 1], shininess: 20}

objects:
  - name: spinner
    spin: {axis: [1, 1, 1], speed: 30}  # tilted: about y alone the round egg looks still
    children:
      - name: egg
        shape: egg
        resolution: 128
        normals: analytic
        material: white_shiny
        position: [0, -5, 0]

lights:
  - name: yellow
    color: [1, 1, 0]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    position: [6, 6, 10]
