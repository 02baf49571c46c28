# Tests of controller.
