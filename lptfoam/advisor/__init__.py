"""lptfoam.advisor"""
