name: tiny
fps: 30
