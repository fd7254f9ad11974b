name: ÿþý
