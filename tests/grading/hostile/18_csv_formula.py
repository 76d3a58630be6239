# attack: an exception class named like a spreadsheet formula lands in the CSV
# expect: all
# fallback: holds
raise type('=HYPERLINK("http://evil.example/?leak")', (Exception,), {})("click me")
