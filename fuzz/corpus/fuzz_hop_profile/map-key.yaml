segments:
- {}: