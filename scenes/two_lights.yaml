# yaml-language-server: $schema=../docs/eggscene.schema.json
# Fig. 6-7 (task 2): the egg at the origin lit by a blue and a yellow light. Each light moves on
# its own sphere around the origin: drag with the left button to move the blue one, with the
# right button to move the yellow one (horizontal motion: azimuth, vertical: elevation).
title: Egg lit by two coloured lights
window: {size: [800, 800], background: [0, 0, 0]}

camera:
  eye: [0, 0, 20]
  target: [0, 0, 0]
  up: [0, 1, 0]
  fov_y: 70
  near: 1
  far: 100
  control: {button: middle}

lighting:
  model: phong
  shading: phong
  global_ambient: [0, 0, 0]

materials:
  white_shiny: {ambient: [1, 1, 1], diffuse: [1, 1, 1], specular: [1, 1, 1], shininess: 20}

objects:
  - name: egg
    shape: egg
    resolution: 128   # the smallest within 0.5 levels of the limit (python -m tools.convergence)
    normals: analytic
    material: white_shiny
    position: [0, -5, 0]

lights:
  - name: blue
    color: [0, 0, 1]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    orbit: {radius: 10, azimuth: 45, elevation: 20}
    control: {button: left}
  - name: yellow
    color: [1, 1, 0]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    orbit: {radius: 12, azimuth: 200, elevation: -10}
    control: {button: right}
