# a config
# nothing here
