# yaml-language-server: $schema=../docs/eggscene.schema.json
# The exercise's own normal formula, r_u x r_v with x_u, x_v, ... by hand: zero at the
# poles and pointing inward on u > 1/2, so that half is dark (only the ambient term lights it).
# Seen from the side, with the light beside the camera: the half towards -z (u < 1/2) is
# lit, the half towards +z is dark. `python -m tools.normals scenes/egg_given_normals.yaml`
# says where.
title: "The exercise's normal formula given by hand: the dark inward half"
window: {size: [800, 800], background: [0, 0, 0]}

camera:
  eye: [20, 0, 0]
  target: [0, 0, 0]
  fov_y: 70

materials:
  white_shiny: {ambient: [1, 1, 1], diffuse: [1, 1, 1], specular: [1, 1, 1], shininess: 20}

objects:
  - name: spinner
    spin: {axis: [0, 1, 0], speed: 30}
    children:
      - name: egg
        shape: parametric
        x: "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u) * cos(pi*v)"
        y: "160*u**4 - 320*u**3 + 160*u**2"
        z: "(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u) * sin(pi*v)"
        resolution: 128
        normals: given
        # r_u x r_v = (y_u z_v - z_u y_v, z_u x_v - x_u z_v, x_u y_v - y_u x_v) with
        # x_u = f'(u) cos(pi v), x_v = -pi f(u) sin(pi v), y_u = g'(u), y_v = 0, z_u = f'(u) sin(pi v),
        # z_v = pi f(u) cos(pi v): the exercise's formula, term by term
        normal:
          - "(640*u**3 - 960*u**2 + 320*u) * (pi*(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u)*cos(pi*v))"
          - "(-450*u**4 + 900*u**3 - 810*u**2 + 360*u - 45)*sin(pi*v) * (-pi*(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u)*sin(pi*v)) - (-450*u**4 + 900*u**3 - 810*u**2 + 360*u - 45)*cos(pi*v) * (pi*(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u)*cos(pi*v))"
          - "-(640*u**3 - 960*u**2 + 320*u) * (-pi*(-90*u**5 + 225*u**4 - 270*u**3 + 180*u**2 - 45*u)*sin(pi*v))"
        material: white_shiny
        position: [0, -5, 0]

lights:
  - name: yellow
    color: [1, 1, 0]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    position: [20, 8, 6]
