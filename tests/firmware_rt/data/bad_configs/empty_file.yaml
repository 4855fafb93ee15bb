# expect: file is empty
