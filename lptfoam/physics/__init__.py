"""lptfoam.physics"""
