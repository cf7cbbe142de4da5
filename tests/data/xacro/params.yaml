height: 0.75
limit: !degrees 90
