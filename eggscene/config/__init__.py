"""Bytes -> `Scene`, every problem located: the YAML node tree (`yamltree`), typed field
readers (`readers`), the walker the field tables drive, `--set` overrides and `load_scene`."""
