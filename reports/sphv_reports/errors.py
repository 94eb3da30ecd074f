"""The one exception bad input raises; generate.py turns it into a message and exit status 2."""


class InputError(Exception):
    """An input file or directory is missing or malformed. The message names the file and the problem."""
