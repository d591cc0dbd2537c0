"""The expression language, where the loader's users and the tools have imported it from:
`eggscene.expression` is its home, below the geometry that evaluates it."""

from eggscene.expression import *  # noqa: F403
from eggscene.expression import __all__  # noqa: F401
