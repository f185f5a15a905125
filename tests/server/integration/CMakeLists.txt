# Tests of the server: integration (see the sources here).
