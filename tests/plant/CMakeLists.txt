# tests/plant: see the files beside this one.
