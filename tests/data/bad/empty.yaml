# expect: - line 0
