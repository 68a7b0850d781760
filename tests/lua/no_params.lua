-- Declares no parameters: key=value arguments to it are an error.
print("no parameters")
