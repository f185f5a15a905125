# Tests of the server: hostile (see the sources here).
