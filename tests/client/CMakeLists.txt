# Client library and isactl tests.
