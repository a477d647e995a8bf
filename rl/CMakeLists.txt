# (issue in progress)
