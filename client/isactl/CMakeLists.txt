# isactl: the command-line client.
