"""Errors the suite raises for bad input."""


class SettingError(ValueError):
    """A value that a scene or command does not accept; names the setting and its range."""


class CheckpointError(ValueError):
    """A checkpoint refused (damaged, foreign, of another problem, out of range); the message is
    one line naming the file and the fix."""
