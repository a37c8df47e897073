# tests/clients: see the files beside this one.
