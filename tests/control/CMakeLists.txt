# tests/control: see the files beside this one.
