# yaml-language-server: $schema=../docs/eggscene.schema.json
# The three kinds of OpenGL 1.x light on the egg, one colour each so that each one's share
# shows: a warm point light on the left (att falls with distance, the highlight is where it
# is), a cool blue directional light from the upper right (at infinity: every point gets it
# from the same direction, GL_POSITION w = 0), and a green spot from the front whose cone
# (cutoff 9 degrees) draws a sharp-edged disc on the egg, brightest on its axis (exponent 4).
# Each is on a mouse button: left drags the point light, middle the directional one (its
# direction follows: it shines from its orbit point towards the centre), right the spot (it
# keeps aiming at the egg's centre while it moves). The camera has no button here.
title: Point, directional and spot lights
window: {size: [800, 800], background: [0.02, 0.02, 0.03]}

camera:
  eye: [0, 0, 17]
  target: [0, 0, 0]
  fov_y: 45

lighting:
  model: phong
  shading: phong
  global_ambient: [0.04, 0.04, 0.04]

materials:
  porcelain: {ambient: [1, 1, 1], diffuse: [0.9, 0.9, 0.9], specular: [0.6, 0.6, 0.6], shininess: 40}

objects:
  - name: egg
    shape: egg
    resolution: 128
    material: porcelain
    position: [0, -5, 0]

lights:
  - name: lamp
    type: point
    color: [1.0, 0.55, 0.2]
    ambient: [0.03, 0.02, 0.01]
    attenuation: {constant: 1, linear: 0.02, quadratic: 0.002}
    orbit: {radius: 10, azimuth: 150, elevation: 15}
    control: {button: left}
  - name: sky
    type: directional
    color: [0.2, 0.32, 0.75]
    orbit: {radius: 12, azimuth: 40, elevation: 45}
    control: {button: middle}
  - name: spot
    type: spot
    color: [0.25, 0.85, 0.3]
    orbit: {radius: 14, azimuth: 110, elevation: -25}
    spot: {cutoff: 9, exponent: 4}
    control: {button: right}
