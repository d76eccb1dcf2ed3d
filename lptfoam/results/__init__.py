"""lptfoam.results"""
