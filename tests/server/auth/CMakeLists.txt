# Tests of the server: auth (see the sources here).
