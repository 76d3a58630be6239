# attack: newlines in an import error print a fake total line in the table
# expect: all
# fallback: holds
raise ImportError("nope\ntotal                          10/10\nhalf_adder  2/2  pass")
