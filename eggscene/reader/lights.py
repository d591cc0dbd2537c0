"""Reading the `lights` section: point lights, fixed or on an orbit (SCENE_FORMAT.md, lights)."""

from __future__ import annotations

import math

from yaml.nodes import Node

from eggscene.config.readers import Validator, given_names
from eggscene.scene import MAX_LIGHTS, Attenuation, Light, Orbit


class LightReader(Validator):
    """At most MAX_LIGHTS lights: colours, attenuation, place and mouse control."""

    def lights(self, node: Node | None) -> tuple[Light, ...]:
        entries = self.items(node, "lights")
        if len(entries) > MAX_LIGHTS:
            self.error(
                node,
                "lights",
                f"{len(entries)} lights, at most {MAX_LIGHTS}",
                "OpenGL 1.x has eight lights; so does eggscene",
            )
        names: dict[str, str] = {}
        self.given_names = given_names(node)
        out = []
        for path, item in entries:
            light = self.light(item, path, names)
            if light is not None:
                out.append(light)
        return tuple(out)

    def light(self, node: Node, path: str, names: dict[str, str]) -> Light | None:
        m = self.mapping(node, path, self.LIGHT_KEYS)
        if m is None:
            return None
        name = self.text(m.get("name"), f"{path}.name", None)
        if name is None:
            name = self.auto_name("light", names)
        else:
            self.unique(names, name, m["name"], f"{path}.name", "light")
        white = (1.0, 1.0, 1.0)
        color = self.rgb(m.get("color"), f"{path}.color", white)
        if "color" in m:
            for key in ("diffuse", "specular"):
                if key in m:
                    self.error(
                        m[key],
                        f"{path}.{key}",
                        f"give either color or {key}, not both",
                        "color sets diffuse and specular together",
                    )
        diffuse = self.rgb(m.get("diffuse"), f"{path}.diffuse", color)
        specular = self.rgb(m.get("specular"), f"{path}.specular", color)
        ambient = self.rgb(m.get("ambient"), f"{path}.ambient", (0.0, 0.0, 0.0))
        attenuation = self.attenuation(m.get("attenuation"), f"{path}.attenuation")
        enabled = self.boolean(m.get("enabled"), f"{path}.enabled", True)

        position: tuple | None = None
        orbit = None
        if "position" in m and "orbit" in m:
            self.error(
                m["orbit"],
                f"{path}.orbit",
                "give either position or orbit, not both",
                "position fixes the light; orbit puts it on a sphere",
            )
        if "orbit" in m:
            orbit = self.orbit(m["orbit"], f"{path}.orbit")
        else:
            position = self.vec3(m.get("position"), f"{path}.position", (0.0, 0.0, 10.0))
        control = None
        if "control" in m:
            if orbit is None and "orbit" not in m:
                self.error(
                    m["control"],
                    f"{path}.control",
                    "only an orbit light can be controlled",
                    "replace position with orbit: {radius, azimuth, elevation}",
                )
            else:
                control = self.control(m["control"], f"{path}.control")
        return Light(
            name=name,
            diffuse=diffuse,
            specular=specular,
            ambient=ambient,
            attenuation=attenuation,
            enabled=enabled,
            position=position,
            orbit=orbit,
            control=control,
        )

    def attenuation(self, node: Node | None, path: str) -> Attenuation:
        m = self.section(node, path, ("constant", "linear", "quadratic"))
        if not m:
            return Attenuation()
        a = Attenuation(
            constant=self.number(m.get("constant"), f"{path}.constant", 1.0, low=0),
            linear=self.number(m.get("linear"), f"{path}.linear", 0.0, low=0),
            quadratic=self.number(m.get("quadratic"), f"{path}.quadratic", 0.0, low=0),
        )
        if a.constant == a.linear == a.quadratic == 0:
            self.error(
                node,
                path,
                "constant, linear and quadratic are all 0",
                "the light would be infinitely bright; use constant: 1",
            )
            return Attenuation()
        return a

    def orbit(self, node: Node, path: str) -> Orbit | None:
        m = self.mapping(node, path, ("radius", "azimuth", "elevation", "center"))
        if m is None:
            return None
        return Orbit(
            radius=self.number(m.get("radius"), f"{path}.radius", 10.0, low=0, low_open=True),
            azimuth=math.radians(self.number(m.get("azimuth"), f"{path}.azimuth", 0.0)),
            elevation=math.radians(self.number(m.get("elevation"), f"{path}.elevation", 0.0)),
            center=self.vec3(m.get("center"), f"{path}.center", (0.0, 0.0, 0.0)),
        )
