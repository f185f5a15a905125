# Tests of the server: journal (see the sources here).
