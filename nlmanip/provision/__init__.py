"""Offline data nlmanip provisions at set-up (`nlmanip setup`), never at run time."""
