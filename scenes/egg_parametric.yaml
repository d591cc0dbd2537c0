# yaml-language-server: $schema=../docs/eggscene.schema.json
# The exercise's egg written as formulas, with normals derived from them: it renders as
# egg_yellow.yaml's built-in egg (same mesh, the same normals to 1e-14 rad).
title: "The exercise's egg as formulas, derived normals"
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
        shape: parametric
        x: "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u) * cos(pi*v)"
        y: "160*u**4 - 320*u**3 + 160*u**2"
        z: "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u) * sin(pi*v)"
        resolution: 128
        normals: derived
        material: white_shiny
        position: [0, -5, 0]

lights:
  - name: yellow
    color: [1, 1, 0]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    position: [6, 6, 10]
