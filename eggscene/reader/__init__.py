"""Reading a YAML node tree into a `Scene`, one module per part of the format."""

from eggscene.reader.scene import SceneReader

__all__ = ["SceneReader"]
