# yaml-language-server: $schema=../docs/eggscene.schema.json
# Fig. 1 of the exercise: GLUT's solid teapot, white material (ka = kd = ks = 1, n = 20), lit by
# one white point light at (0, 0, 10) with attenuation 1 / (1 + 0.05 d + 0.001 d^2).
title: "Fig. 1: teapot lit by a white light"
window: {size: [800, 800], background: [0, 0, 0]}

camera:
  eye: [0, 0, 10]
  target: [0, 0, 0]
  fov_y: 70
  near: 1
  far: 100

lighting:
  model: phong
  shading: phong

materials:
  white: {ambient: [1, 1, 1], diffuse: [1, 1, 1], specular: [1, 1, 1], shininess: 20}

objects:
  - name: teapot
    shape: teapot
    size: 3
    material: white
    rotation: {axis: [1, 0, 0], angle: 20}

lights:
  - name: white
    color: [1, 1, 1]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    position: [0, 0, 10]
