# GUI tests are added below.
