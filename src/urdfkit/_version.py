"""The package version, at the bottom layer so every module (the CLI's ``--version`` too) can
import it without importing the top-level package; hatch reads it from here."""

__version__ = "0.1.0"
