from ._cablelash import __version__  # noqa
